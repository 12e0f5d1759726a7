"""What the test run collects: simulator/env.py needs the optional extra ``[env]``
(pettingzoo, gymnasium); without it its doctest is left out, as tests/simulator/test_env.py
skips itself."""

import importlib.util

_ENV = all(importlib.util.find_spec(name) for name in ("pettingzoo", "gymnasium"))
collect_ignore = [] if _ENV else ["simulator/env.py"]
