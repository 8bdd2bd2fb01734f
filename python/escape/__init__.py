"""escape: transition and escape dynamics across index-1 saddles, from Python.

The C++ library's catalogue and computations on numpy arrays and plain dicts:

    import escape
    escape.models()                                   # the catalogue (plugins included)
    escape.linearize("cr3bp", {"preset": "earth-moon"}, "L1")["omegas"]
    t = escape.transition("ball", {"omega": 1, "c_d": 0.5}, energy=0.01, section="dx=-0.02")
    b = escape.boundary("ball", {"omega": 1, "c_d": 0.5}, energy=0.01, section="dx=-0.02",
                        method="bisection", rays=128)
    branch = escape.continue_equilibrium("pcr3bp", {"drag": "external"}, "L1", "c_h", 0.2)

Every command of the `escape` tool is also available, in-process, as escape.command(name,
option=value, ...): its JSON output as a dict (numeric lists as numpy arrays), or its text
(str) where the tool prints text (help, CSV). The defaults are the tool's.

Exceptions, the same for every function:
    TypeError            an argument of the wrong type (a bool or a string where a number is
                         expected, None for a required argument, an unknown keyword)
    ValueError           a bad input value (a negative energy, too few points, an unknown
                         model or parameter, a section that is not a position); the message
                         names the argument and the value
    escape.UsageError    (a ValueError) a malformed command for escape.command: an unknown
                         command or option, a missing required option
    RuntimeError         a computation that failed (an equilibrium that does not converge, a
                         saddle of the wrong type, a boundary with too few points)
    escape.Incomplete    (a RuntimeError) a command that stopped short of what was asked;
                         what it produced is in .result
    KeyboardInterrupt    Ctrl-C: long computations poll for it and stop within a fraction of a
                         second; the next call runs normally
Long computations release the GIL, so threads can run them side by side.
"""

import json
import numbers
import os
import warnings

import numpy as np

from . import _escape
from ._escape import UsageError

__version__ = _escape.version
__all__ = ["models", "load_plugin", "equilibria", "linearize", "transition", "boundary",
           "command", "continue_equilibrium", "lyapunov", "minimum_escape_speed",
           "UsageError", "Incomplete"]


class Incomplete(RuntimeError):
    """A computation stopped short of what was asked; `result` holds what it produced."""

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result


# --- argument types: TypeError naming the argument (the values are the library's to check)

def _describe(value):
    return f"{type(value).__name__} {value!r}"


def _is_number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _number(function, name, value):
    if not _is_number(value):
        raise TypeError(f"{function}(): {name} must be a number, got {_describe(value)}")
    return float(value)


_INT_MAX = 2**31 - 1


def _count(function, name, value):
    if not isinstance(value, numbers.Integral) or isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{function}(): {name} must be an int, got {_describe(value)}")
    value = int(value)
    if not -_INT_MAX <= value <= _INT_MAX:
        raise ValueError(f"{function}(): {name} = {value} is out of range (|{name}| <= {_INT_MAX})")
    return value


def _text(function, name, value):
    if not isinstance(value, str):
        raise TypeError(f"{function}(): {name} must be a str, got {_describe(value)}")
    return value


def _required(function, name, value):
    if value is None:
        raise TypeError(f"{function}(): {name} is required")
    return value


def _parameters(function, name, value):
    """The model's parameters: a dict of names to numbers or strings (None: the defaults)."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise TypeError(f"{function}(): {name} must be a dict of parameter values such as "
                        f"{{'c_d': 0.5}}, got {_describe(value)}")
    for key, v in value.items():
        if not isinstance(key, str):
            raise TypeError(f"{function}(): {name} keys must be parameter names (str), got "
                            f"{_describe(key)}")
        if not (_is_number(v) or isinstance(v, str)):
            raise TypeError(f"{function}(): {name}[{key!r}] must be a number or a str, got "
                            f"{_describe(v)}")
    return {k: v if isinstance(v, str) else int(v) if isinstance(v, numbers.Integral) else float(v)
            for k, v in value.items()}


# --- the native functions

def models():
    """The model catalogue (built-in and loaded plugins) as a list of dicts."""
    return _escape.models()


def load_plugin(path):
    """Loads a model plugin (escape_add_model); returns the names of the models it added."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"load_plugin(): path must be a str or a path, got {_describe(path)}")
    return _escape.load_plugin(os.fspath(path))


def equilibria(model, parameters=None):
    """The model's named equilibria, each with its guess (a numpy array)."""
    return _escape.equilibria(_text("equilibria", "model", model),
                              _parameters("equilibria", "parameters", parameters))


def linearize(model, parameters=None, equilibrium=None):
    """Equilibrium, linearization and N-DOF symplectic normal form of a saddle.

    equilibrium: its name (None: the model's first), as `escape linearize --equilibrium`.
    """
    f = "linearize"
    return _escape.linearize(_text(f, "model", model), _parameters(f, "parameters", parameters),
                             "" if equilibrium is None else _text(f, "equilibrium", equilibrium))


def transition(model, parameters=None, equilibrium=None, energy=None, section=None, points=64):
    """The linear transition tube / ellipsoid's trace on a section, in any number of DOF.

    As `escape transition` (the same checks and defaults): energy h > 0 (required, finite,
    and within the model's scale: a trace that would not be finite is refused), section
    "COORD=VALUE" or "dCOORD=VALUE" (required, a position coordinate), points sampled on
    the trace, 3 .. 1000000 (default 64). Returns kind, state, free_coordinates,
    displacement, empty (and reason), and for a trace that is not empty center,
    semi_axes, axes, shape, volume and points (points x (2N-2)).
    """
    f = "transition"
    return _escape.transition(
        _text(f, "model", model), _parameters(f, "parameters", parameters),
        "" if equilibrium is None else _text(f, "equilibrium", equilibrium),
        _number(f, "energy", _required(f, "energy", energy)),
        _text(f, "section", _required(f, "section", section)), _count(f, "points", points))


_BOUNDARY_TOLERANCE = 1e-10  # escape boundary --tol


def boundary(model, parameters=None, equilibrium=None, energy=None, section=None,
             method="bisection", rays=128, threads=None, tol=None):
    """The boundary of transit orbits on a section of a model of any number of degrees of freedom.

    As `escape boundary` (the same checks and defaults): method "bisection" (default),
    "manifold", "ellipsoid" (damped saddles, 2 degrees of freedom) or "linear"; rays 3 ..
    (default 128; for N > 2 degrees of freedom the directions on the sphere S^(2N-3)); threads
    >= 1 (None, the default: all hardware threads; 0 means the same); tol > 0 (bisection and
    manifold only; None, the default: 1e-10). Returns the fields of the tool's JSON by the
    same names, numeric lists as numpy arrays: method, degrees_of_freedom, points (the points
    found, each a dict of direction, radius, point and state), summary (rays, rays_ok,
    rays_failed, integrations, undecided, retries, wall_time, cpu_time, threads, tolerance,
    stop), the method's own dict (neck, manifold or ellipsoid), failed_rays (each direction
    and reason), linear_trace, and message. Fewer than 3 points in 2 DOF (none in N) is a
    RuntimeError; some failed rays escape.Incomplete, with the points found in its .result
    (the tool's exit code 1).
    """
    f = "boundary"
    method = _text(f, "method", method)
    if method in ("linear", "ellipsoid") and tol is not None:
        raise ValueError(f"{f}(): tol does not apply to method {method!r} (it is iterated to "
                         "its own tolerances, or not at all)")
    if method == "linear" and threads is not None:
        raise ValueError(f"{f}(): threads does not apply to method 'linear' (the linear trace "
                         "is closed-form: no rays are solved)")
    result = _arrays(_escape.boundary(
        _text(f, "model", model), _parameters(f, "parameters", parameters),
        "" if equilibrium is None else _text(f, "equilibrium", equilibrium),
        _number(f, "energy", _required(f, "energy", energy)),
        _text(f, "section", _required(f, "section", section)), method,
        _count(f, "rays", rays), 0 if threads is None else _count(f, "threads", threads),
        _BOUNDARY_TOLERANCE if tol is None else _number(f, "tol", tol)))
    summary = result["summary"]
    if method != "linear" and summary["rays_failed"] > 0:
        # As the tool: a boundary with failed rays is incomplete (exit 1 with its points).
        raise Incomplete(f"{f}(): INCOMPLETE boundary: {summary['rays_failed']} of "
                         f"{summary['rays']} rays failed ({result['message']}); the points "
                         "found are in .result", result)
    return result


# --- the commands of the tool

def _arrays(value):
    """JSON output with every list of numbers (or of such lists) as a numpy array."""
    if isinstance(value, dict):
        return {k: _arrays(v) for k, v in value.items()}
    if isinstance(value, list):
        if value and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
            return np.asarray(value, dtype=float)
        converted = [_arrays(x) for x in value]
        if (converted and all(isinstance(x, np.ndarray) for x in converted)
                and len({x.shape for x in converted}) == 1):
            return np.stack(converted)
        return converted
    return value


def _option_value(name, key, value):
    if _is_number(value):
        return repr(float(value)) if not isinstance(value, numbers.Integral) else str(int(value))
    if isinstance(value, str):
        return value
    raise TypeError(f"command(): {key} must be a number, a str, True (a switch) or "
                    f"None / False (left out), got {_describe(value)}")


def _arguments(name, options):
    args = []
    for key, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if key == "set":
            for parameter, v in _parameters("command", "set", value).items():
                args += ["--set", f"{parameter}={_option_value(name, f'set[{parameter!r}]', v)}"]
        elif value is True:
            args.append(flag)
        else:
            args += [flag, _option_value(name, key, value)]
    return args


# The commands that print text unless asked for JSON (--json): command() asks for it unless
# json=False is given.
_TEXT_BY_DEFAULT = ("continue", "impulse", "lyapunov", "models")


def _returns_text(name, options):
    return (options.get("help") is True or options.get("csv") is True
            or (name in _TEXT_BY_DEFAULT and options.get("json") is False))


def command(name, **options):
    """Runs `escape <name> --option value ...` in-process, with the tool's defaults.

    Options are the command's, underscores for dashes (energy_range for --energy-range);
    True for a switch, None or False to leave an option out; set={...} for the model's
    parameters. Returns the JSON output as a dict (or list), numeric lists as numpy arrays;
    the commands that print text by default (continue, impulse, lyapunov, models) are
    asked for JSON. The text itself (a str) where it is what was asked for: help=True,
    csv=True, or json=False for those commands. The tool's warnings arrive as
    RuntimeWarning. Raises UsageError, ValueError, RuntimeError with the tool's message, or
    Incomplete (with .result) when the tool printed a result but says it is incomplete.
    """
    name = _text("command", "name", name)
    args = _arguments(name, options)
    text = _returns_text(name, options)
    if name in _TEXT_BY_DEFAULT and not text and "--json" not in args:
        args.append("--json")
    code, out, err = _escape.run_command(name, args)
    for line in err.splitlines():
        if line.startswith("escape: warning: "):
            warnings.warn(line.removeprefix("escape: warning: "), RuntimeWarning, stacklevel=2)
    if text:
        result = out
    else:
        result = _arrays(json.loads(out)) if out.strip() else None
    if code != 0:
        errors = [line.removeprefix("escape: error: ") for line in err.splitlines()
                  if line.startswith("escape: error: ")]
        message = "; ".join(errors) or err.strip() or f"escape {name} exited with code {code}"
        if result is not None:
            raise Incomplete(message, result)
        raise RuntimeError(message)
    return result


def continue_equilibrium(model, parameters, equilibrium, parameter, to, **options):
    """Pseudo-arclength continuation of an equilibrium in one parameter (escape continue)."""
    f = "continue_equilibrium"
    return command("continue", model=_text(f, "model", model),
                   set=_parameters(f, "parameters", parameters),
                   **{"from": None if equilibrium is None else _text(f, "equilibrium",
                                                                     equilibrium)},
                   param=_text(f, "parameter", parameter), to=_number(f, "to", to), **options)


def lyapunov(model, parameters, equilibrium, energy_range, **options):
    """The Lyapunov family of a conservative saddle (escape lyapunov); energy_range (a, b)."""
    f = "lyapunov"
    if isinstance(energy_range, (str, bytes)) or not hasattr(energy_range, "__len__"):
        raise TypeError(f"{f}(): energy_range must be a pair (low, high) of numbers, got "
                        f"{_describe(energy_range)}")
    if len(energy_range) != 2:
        raise ValueError(f"{f}(): energy_range must be a pair (low, high), got "
                         f"{len(energy_range)} values: {list(energy_range)!r}")
    low, high = (_number(f, f"energy_range[{k}]", v) for k, v in enumerate(energy_range))
    return command("lyapunov", model=_text(f, "model", model),
                   set=_parameters(f, "parameters", parameters),
                   equilibrium=None if equilibrium is None else _text(f, "equilibrium",
                                                                      equilibrium),
                   energy_range=f"{low!r}:{high!r}", **options)


def minimum_escape_speed(model, parameters, at, **options):
    """The smallest kick that escapes from the configuration `at` (escape impulse)."""
    f = "minimum_escape_speed"
    return command("impulse", model=_text(f, "model", model),
                   set=_parameters(f, "parameters", parameters), at=_text(f, "at", at), **options)
