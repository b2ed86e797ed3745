"""`python -m offboard ...` is the `offboard` command."""
import sys

from .cli import main

sys.exit(main())
