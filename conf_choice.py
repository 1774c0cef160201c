"""One clear line for a bad command line of an entry point (a misspelt key, a wrong value, an
unknown config-group option such as `goal=` or `scenario=`), before Hydra's multi-line error."""

from __future__ import annotations

import sys
from pathlib import Path

CONF = Path(__file__).resolve().parent / "conf"


def check_choice(argv: list[str], group: str, prog: str) -> None:
    """An unknown option of config group `group` stops with one line listing the options."""
    known = sorted(p.stem for p in (CONF / group).glob("*.yaml"))
    for a in argv:
        if a.startswith(f"{group}="):
            for name in a.split("=", 1)[1].split(","):   # multirun lists too
                if name not in known:
                    print(f"{prog}: error: unknown {group} {name!r}; {group}s: "
                          f"{', '.join(known)}", file=sys.stderr)
                    sys.exit(2)


def check_overrides(argv: list[str], config_name: str, prog: str,
                    groups: tuple[str, ...] = ()) -> None:
    """Compose the config with the command line's overrides before Hydra runs, so that a wrong
    key, a wrong value or an unknown group option stops with one line (Hydra's own message
    spans several); an unknown option of one of `groups` gets the list of its options (as
    `check_choice`). Flags (`-m`, `--cfg`, ...) and `hydra.` overrides are left to Hydra."""
    for group in groups:
        check_choice(argv, group, prog)
    if any(a.startswith("-") for a in argv):
        return
    from hydra import compose, initialize_config_dir

    overrides = [a for a in argv if not a.lstrip("+~").startswith(("hydra.", "hydra/"))]
    try:
        with initialize_config_dir(config_dir=str(CONF), version_base=None):
            compose(config_name, overrides=overrides)
    except Exception as e:  # Hydra and OmegaConf raise several kinds; all are config errors
        skip = ("full_key", "object_type", "reference_type", "Config search path", "provider=")
        parts, err = [], e
        while err is not None:
            lines = [ln.strip() for ln in str(err).splitlines()]
            parts.append(" ".join(ln for ln in lines if ln and not ln.startswith(skip)))
            err = err.__cause__
        print(f"{prog}: error: {': '.join(dict.fromkeys(p for p in parts if p))}",
              file=sys.stderr)
        sys.exit(2)
