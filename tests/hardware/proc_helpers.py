import signal


def interruptible() -> None:
    """``preexec_fn`` of a child that a test stops with Ctrl-C (SIGINT), as a terminal would.

    A shell starts background jobs with SIGINT ignored and a child inherits that; Python then
    installs no KeyboardInterrupt handler, and the SIGINT the test sends would do nothing.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)
