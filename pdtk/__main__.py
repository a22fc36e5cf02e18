import sys

from pdtk.cli import main

sys.exit(main())
