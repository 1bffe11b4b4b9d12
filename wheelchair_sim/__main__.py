import sys

from wheelchair_sim.cli import main

sys.exit(main())
