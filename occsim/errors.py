"""The one exception type that the command line turns into a one-line message and exit code 2."""


class OccsimInputError(ValueError):
    """Bad user input: an unknown scenario, a malformed file, an out-of-range value.

    The message is a single line that names the problem; the CLI prints it without a
    traceback and exits with status 2.
    """
