"""Allow ``python -m fusevib``."""

from fusevib.cli import main

raise SystemExit(main())
