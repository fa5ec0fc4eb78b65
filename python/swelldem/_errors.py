"""swelldem's two failures as Python exceptions (raised by every function of the package)."""


class InputError(ValueError):
    """Something the caller gave is wrong: an option's value, a file's cell, a scene key.

    ``message`` is the command line's message (``swelldem`` prints it after ``input error:``);
    ``file``, ``line`` and ``column`` say where, when the value came from a file (else None);
    ``column_name`` is the header of a table's column when known.
    """

    def __init__(self, message, file=None, line=None, column=None, column_name=None):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        self.column_name = column_name


class NumericalError(RuntimeError):
    """A computation could not give a trustworthy number: a DEM stability guard, a fit that
    cannot be identified, eq. 2 rejected by the lack-of-fit test.

    ``message`` names the guard or the fit's failure; ``result`` holds what was computed
    before the refusal when there is something (a fit's result, a stopped run's curve), else None.
    """

    def __init__(self, message, result=None):
        super().__init__(message)
        self.message = message
        self.result = result
