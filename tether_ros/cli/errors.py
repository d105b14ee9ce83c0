"""Errors that command-line verbs raise for input that parses but is not valid."""


class UsageError(Exception):
    """Input accepted by argparse but rejected by the verb (bad file, invalid scenario, ...).

    `tether_ros.cli.main.main` reports it as `tether <verb>: error: <message>` on stderr and exits
    with status 2, the status argparse uses for its own usage errors.
    """
