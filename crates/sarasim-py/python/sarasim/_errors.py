"""The exceptions sarasim raises (defined in Python so that they can be subclassed, pickled
and constructed in tests like any other exception)."""

from typing import Any, Dict, List, Optional, Sequence

__all__ = ["ScenarioError", "SimulationError"]


class ScenarioError(ValueError):
    """A scenario that cannot be loaded: TOML syntax, schema (unknown key, wrong type), a bad
    ``set=`` override or invalid values, located like the CLI's messages.

    Attributes:
        message: the whole message, with the source line and a caret (``str(err)``).
        kind: ``"syntax"``, ``"schema"``, ``"override"``, ``"invalid"``, or ``"input"`` for
            anything else wrong with the input (an unreadable file, a phase the scenario does
            not configure, a bad sweep range or campaign size).
        path: the file the error is in (as given to ``load``), or None when it is in a
            ``set=`` value or has no location.
        line: the line in that file, 1-based, or None.
        column: the column, 1-based in characters, or None.
        key: the dotted key path (``"platform.mass_kg"``), or None.
        diagnostics: every problem (an invalid scenario reports all of them), each a dict
            with ``key``, ``message``, ``path``, ``line``, ``column``, ``note``.
    """

    def __init__(
        self,
        message: str,
        *,
        kind: str = "input",
        path: Optional[str] = None,
        line: Optional[int] = None,
        column: Optional[int] = None,
        key: Optional[str] = None,
        diagnostics: Sequence[Dict[str, Any]] = (),
    ) -> None:
        super().__init__(message)
        self.message = message
        self.kind = kind
        self.path = path
        self.line = line
        self.column = column
        self.key = key
        self.diagnostics: List[Dict[str, Any]] = list(diagnostics)

    def __reduce__(self):  # keep the attributes through pickle (multiprocessing)
        return (_rebuild, (type(self), self.message, self.__dict__.copy()))


class SimulationError(RuntimeError):
    """A phase failed (the integrator, or a model), like the CLI's exit code 1.

    Attributes:
        message: the error as the CLI prints it (``str(err)``).
        phase: the phase that failed (``"descent"``).
        time_s: the time of the failure in s, or None when the phase could not start.
        state: the state at the failure, formatted, or None.
        partial: a ``Mission`` with the phases that finished before the failure, or None when
            the error did not come from ``Scenario.run``.
    """

    def __init__(
        self,
        message: str,
        *,
        phase: str,
        time_s: Optional[float] = None,
        state: Optional[str] = None,
        partial: Any = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.phase = phase
        self.time_s = time_s
        self.state = state
        self.partial = partial

    def __reduce__(self):
        d = self.__dict__.copy()
        d["partial"] = None  # a Mission does not pickle
        return (_rebuild, (type(self), self.message, d))


def _rebuild(cls, message, attributes):
    err = cls.__new__(cls)
    Exception.__init__(err, message)
    err.__dict__.update(attributes)
    return err
