"""``python -m hingeless``: the command line."""

from hingeless.interfaces.cli import main

main()
