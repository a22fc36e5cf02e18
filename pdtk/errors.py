"""User-facing errors: one clear message, no traceback from deep inside a library."""


class PdtkError(Exception):
    """An error caused by the user's input or environment; the CLI prints it and exits with status 2."""


class ParameterError(PdtkError, ValueError):
    """Invalid model parameters. The message lists every problem, one per line."""

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


class UnknownModelError(PdtkError, KeyError):
    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class UndefinedError(PdtkError, ValueError):
    """A closed form has no value at the requested point (e.g. a return map at a separatrix)."""
