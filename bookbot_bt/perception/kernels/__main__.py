"""``python -m bookbot_bt.perception.kernels``: compile or load every kernel now."""

from bookbot_bt.perception.kernels.warm import main

raise SystemExit(main())
