"""The one exception the verifier raises for input it cannot use."""


class InputError(ValueError):
    """Unreadable or invalid input (scenario, plan CSV, mesh, options).

    The message is one line and names the file (and the key, line or field) that is wrong.
    The command-line program turns it into exit code 2.
    """
