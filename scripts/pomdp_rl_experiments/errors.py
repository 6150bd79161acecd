"""The one error type of bad user input: an experiment file, a results tree or a command line
that cannot be used. Every tool stops with its message and exit code 2 before anything runs."""

BAD_INPUT_EXIT_CODE = 2


class BadInput(Exception):
    """Bad input; the message names the file and the field, and the allowed values."""
