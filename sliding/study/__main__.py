"""``python -m sliding.study``: the comparison study's command line (:func:`sliding.study.main`)."""

import sys

from .cli import main

sys.exit(main())
