import sys

from wbl_mujoco.cli import main

sys.exit(main())
