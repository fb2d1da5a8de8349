import sys

from hilbench.schema import main

sys.exit(main())
