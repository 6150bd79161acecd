"""The one error type of bad user input: an experiment file, a results tree or a command line
that cannot be used. Every tool stops with its message and exit code 2 before anything runs."""
import sys

BAD_INPUT_EXIT_CODE = 2


class BadInput(Exception):
    """Bad input; the message names the file and the field, and the allowed values."""


def exit_code_of(action):
    """Runs a tool's action and turns its errors into messages and exit codes: 2 for bad input,
    1 for a failed run, 130 for Ctrl-C."""
    try:
        return action()
    except BadInput as e:
        print(f"error: {e}", file=sys.stderr)
        return BAD_INPUT_EXIT_CODE
    except RuntimeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
