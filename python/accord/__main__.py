"""``python -m accord``: the same as the ``accord`` command."""

from accord._entry import main

raise SystemExit(main())
