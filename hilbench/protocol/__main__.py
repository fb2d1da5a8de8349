"""`python -m hilbench.protocol --connect HOST:PORT --system module:Class`: `hilbench control`."""

import sys

from hilbench.protocol.serve import control_main

sys.exit(control_main(sys.argv[1:]))
