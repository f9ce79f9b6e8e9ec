"""Which creep-force law a run uses: the law names, the global default, and the
precedence command line > design > default (:func:`resolve_creep`).

Kept apart from :mod:`mbs.creep` (whose FASTSIM kernel imports numba) so that the command
line can offer and check the laws and their options (:func:`law_options`) without loading
any of them; :mod:`mbs.creep` imports from here, never the other way.
"""

from __future__ import annotations

import math
import numbers

from railval.errors import InputError

LAWS = ("polach", "fastsim", "she", "linear")
#: the simulator's default law (every command, unless the command line or the design
#: names another): FASTSIM with Kalker's three flexibilities — it reduces to Kalker's
#: linear forces for any small combined creepage (0.19 %) and resolves the traction over
#: the patch (local slip under spin), at about twice the cost of SHE per simulated second;
#: the measurements and the reasons: docs/theory/creep.md
DEFAULT_LAW = "fastsim"
#: options a law runs with in a simulation when it is selected without options: Polach
#: with k_A = k_S = 1 and constant friction ("kalker" set), whose initial slope for pure
#: creepage is Kalker's like every other law's (the law function's own default is the
#: reduced "dry" set, 0.70 of Kalker's slope: one option away, ``parameters=dry``)
RUN_DEFAULT_OPTIONS = {"polach": {"parameters": "kalker"}}


_SOURCE = "creep law"


def law_options(law, **options):
    """Validated, complete keyword options of a law (defaults filled in).

    Parameters
    ----------
    law : str
        One of :data:`LAWS`.
    **options
        ``polach``: ``parameters`` (a name of :data:`POLACH_PARAMETER_SETS`, default
        ``"dry"``), overrides ``k_A``, ``k_S``, ``A``, ``B`` [s/m] and ``constant_mu``
        (bool: A = 1, B = 0). ``fastsim``: ``nx``, ``ny`` (int ≥ 2), ``bound``
        (``"elliptic"``/``"parabolic"``), ``flexibility`` (``"kalker"``/``"blended"``),
        ``richardson`` (bool). ``she``, ``linear``: none.

    Returns
    -------
    dict
        The keyword arguments for the law's function (``polach``: k_A, k_S, A, B;
        ``fastsim``: nx, ny, bound, flexibility, richardson).

    Raises
    ------
    InputError
        Unknown law or option, or an option value out of range.
    """
    # the laws' own modules hold their parameter sets (imported here, not at module
    # import: the FASTSIM module compiles with numba, and the command line names the laws
    # without loading them)
    from mbs.creep_fastsim import BOUNDS, FLEXIBILITIES, NX_DEFAULT, NY_DEFAULT
    from mbs.creep_polach import POLACH_PARAMETER_SETS
    if law not in LAWS:
        raise InputError(_SOURCE, "law", law, "one of " + ", ".join(LAWS))
    if law == "polach":
        allowed = {"parameters", "k_A", "k_S", "A", "B", "constant_mu"}
        _no_unknown(law, options, allowed)
        name = options.get("parameters", "dry")
        if name not in POLACH_PARAMETER_SETS:
            raise InputError(_SOURCE, "polach.parameters", name,
                             "one of " + ", ".join(POLACH_PARAMETER_SETS))
        ps = POLACH_PARAMETER_SETS[name]
        out = {k: float(options.get(k, ps[k])) for k in ("k_A", "k_S", "A", "B")}
        if options.get("constant_mu", False):
            out["A"], out["B"] = 1.0, 0.0
        if not (0.0 < out["k_S"] <= out["k_A"] <= 1.0):
            raise InputError(_SOURCE, "polach.k_A, k_S", (out["k_A"], out["k_S"]),
                             "0 < k_S <= k_A <= 1 (Polach 2005)")
        if not 0.0 <= out["A"] <= 1.0:
            raise InputError(_SOURCE, "polach.A", out["A"], "0 <= A <= 1")
        if not (out["B"] >= 0.0 and math.isfinite(out["B"])):
            raise InputError(_SOURCE, "polach.B", out["B"], "a finite B >= 0 [s/m]")
        return out
    if law == "fastsim":
        allowed = {"nx", "ny", "bound", "flexibility", "richardson"}
        _no_unknown(law, options, allowed)
        out = {"nx": options.get("nx", NX_DEFAULT), "ny": options.get("ny", NY_DEFAULT),
               "bound": options.get("bound", "elliptic"),
               "flexibility": options.get("flexibility", "kalker"),
               "richardson": bool(options.get("richardson", True))}
        for k in ("nx", "ny"):
            v = out[k]
            if isinstance(v, bool) or not isinstance(v, numbers.Integral) or v < 2:
                raise InputError(_SOURCE, f"fastsim.{k}", v, "an integer >= 2")
            out[k] = int(v)
        if out["bound"] not in BOUNDS:
            raise InputError(_SOURCE, "fastsim.bound", out["bound"],
                             "one of " + ", ".join(BOUNDS))
        if out["flexibility"] not in FLEXIBILITIES:
            raise InputError(_SOURCE, "fastsim.flexibility", out["flexibility"],
                             "one of " + ", ".join(FLEXIBILITIES))
        return out
    _no_unknown(law, options, set())
    return {}


def _no_unknown(law, options, allowed):
    for k in options:
        if k not in allowed:
            raise InputError(_SOURCE, f"{law} option", k,
                             ("one of " + ", ".join(sorted(allowed))) if allowed
                             else "no options for this law")


def checked_law_options(law, options, source, field="creep_options", law_field="creep_law"):
    """:func:`law_options` with the error naming ``source`` (a file, ``"command line"``)
    and the field there (``wheel_rail.creep_options.k_S``, ``--creep-option``).

    Returns the law's complete keyword options (as :func:`law_options`)."""
    if law not in LAWS:
        raise InputError(source, law_field, law, "one of " + ", ".join(LAWS))
    if options is None:
        options = {}
    if not isinstance(options, dict):
        raise InputError(source, field, options, "a table of option = value")
    try:
        return law_options(law, **options)
    except InputError as exc:
        unknown = exc.field.endswith(" option")        # the value is the option's name
        sub = str(exc.value) if unknown else exc.field.split(".", 1)[-1]
        name = field if field.startswith("--") else f"{field}.{sub}"
        raise InputError(source, name, exc.value,
                         f"{exc.expected} (option {sub!r} of the {law!r} law)") from None


def parse_law_options(text, source="command line", field="--creep-option") -> dict:
    """Law options from ``"key=value[,key=value…]"`` text (the command line, a campaign):
    integers, then floats, then ``true``/``false``, else the text itself
    (``"parameters=dry,k_S=0.3"`` → ``{"parameters": "dry", "k_S": 0.3}``). Repeated or
    empty keys raise :class:`InputError`. ``None`` or ``""`` gives ``{}``."""
    out = {}
    if text is None:
        return out
    items = text if isinstance(text, (list, tuple)) else [text]
    for item in items:
        for part in str(item).split(","):
            part = part.strip()
            if not part:
                continue
            key, eq, value = part.partition("=")
            key, value = key.strip(), value.strip()
            if not eq or not key or not value:
                raise InputError(source, field, part, "key=value, e.g. parameters=dry")
            if key in out:
                raise InputError(source, field, part, f"each option once ({key!r} twice)")
            out[key] = _option_value(value)
    return out


def _option_value(text: str):
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    return text


class CreepChoice:
    """The creep law of a run after precedence (command line > design > global default):
    ``law``, ``options`` (as given, for the record), ``kwargs`` (complete, validated) and
    ``origin`` (``"command line"``, the design file, or ``"default"``)."""

    def __init__(self, law, options, kwargs, origin):
        self.law, self.options, self.kwargs, self.origin = law, dict(options), kwargs, origin

    def as_dict(self) -> dict:
        return {"law": self.law, "options": dict(self.options), "origin": self.origin}

    def __repr__(self):
        return f"CreepChoice({self.law!r}, {self.options!r}, origin={self.origin!r})"


def resolve_creep(law=None, options=None, design_law=None, design_options=None,
                  source="run specification", design_source="design",
                  fields=("creep_law", "creep_options")) -> CreepChoice:
    """The law and options of a run by precedence: the caller's (command line, analysis
    settings) > the design's ``[wheel_rail]`` ``creep_law``/``creep_options`` > the global
    :data:`DEFAULT_LAW`.

    Options: ``options`` if given (they apply to the resolved law, also to the design's or
    the default law when ``law`` is None); else the design's options when the resolved law
    is the design's; else :data:`RUN_DEFAULT_OPTIONS` of the law. Validated here: one
    :class:`InputError` naming ``source`` (or ``design_source``), field and value;
    ``fields`` are the names of the caller's law and options in ``source`` (e.g.
    ``("--creep-law", "--creep-option")``)."""
    if law is not None:
        origin, law_where, law_field = source, source, fields[0]
    elif design_law is not None:
        law, origin = design_law, design_source
        law_where, law_field = design_source, "wheel_rail.creep_law"
    else:
        law, origin, law_where, law_field = DEFAULT_LAW, "default", "default", "creep_law"
    if law not in LAWS:
        raise InputError(law_where, law_field, law, "one of " + ", ".join(LAWS))
    if options is not None:
        opts, where, field = options, source, fields[1]
    elif design_law is not None and law == design_law and design_options is not None:
        opts, where, field = design_options, design_source, "wheel_rail.creep_options"
    else:
        opts, where, field = RUN_DEFAULT_OPTIONS.get(law, {}), "default", "creep_options"
    kwargs = checked_law_options(law, opts, where, field)
    return CreepChoice(law, opts, kwargs, origin)


def check_options_text(text, options, source, field):
    """Campaign check of a ``creep_options`` text (``"key=value,…"``): it parses, and
    when the case names its ``creep_law`` the options are valid for that law (with the
    design's own law, None, they are checked when the case runs)."""
    opts = parse_law_options(text, source, field)
    law = options.get("creep_law")
    if law is not None:
        checked_law_options(law, opts, source, field)
