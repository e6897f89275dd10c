"""The one error type that the CLI turns into a clear message and exit status 2."""

from __future__ import annotations


def printable(text: str) -> str:
    """Non-printable characters escaped (a newline in a key or a path must not split the one line)."""
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)


class InputError(Exception):
    """Bad input: names the file, the key path and what was expected.

    Raised by loaders and stages for anything the user can fix (a bad cell file,
    a missing mesh, an unreachable joint). The CLI prints ``str(err)`` and exits 2.
    """

    def __init__(self, file: str, key: str, expected: str) -> None:
        self.file = str(file)
        self.key = key
        self.expected = expected
        where = f"{self.file}: {key}" if key else self.file
        super().__init__(printable(f"{where}: {expected}"))

    def __reduce__(self):  # raised in a worker process, re-raised in the parent
        return (InputError, (self.file, self.key, self.expected))


class PlanningError(InputError):
    """The input is well formed but no feasible plan was found (an air move no attempt
    could make collision-free, robots interlocks cannot keep apart): names the file,
    the key of what to change and what was tried. Exit status 2, like bad input."""

    def __reduce__(self):
        return (PlanningError, (self.file, self.key, self.expected))
