import sys

from weldop.cli import main

sys.exit(main())
