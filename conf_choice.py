"""One clear line for an unknown config-group option (`goal=`, `scenario=`), before Hydra's
multi-line error."""

from __future__ import annotations

import sys
from pathlib import Path

CONF = Path(__file__).resolve().parent / "conf"


def check_choice(argv: list[str], group: str, prog: str) -> None:
    known = sorted(p.stem for p in (CONF / group).glob("*.yaml"))
    for a in argv:
        if a.startswith(f"{group}="):
            for name in a.split("=", 1)[1].split(","):   # multirun lists too
                if name not in known:
                    print(f"{prog}: error: unknown {group} {name!r}; {group}s: "
                          f"{', '.join(known)}", file=sys.stderr)
                    sys.exit(2)
