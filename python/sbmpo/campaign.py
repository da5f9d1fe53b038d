"""python3 -m sbmpo.campaign SCENARIO.yaml --out DIR [--scheduler tcp://HOST:PORT] ...: the command
of sbmpo._campaign (see its docstring). The function is sbmpo.campaign (from sbmpo import
campaign); this module only runs the command."""
import sys

from sbmpo._campaign import main

if __name__ == "__main__":
    sys.exit(main())
