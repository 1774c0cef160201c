"""One clear line for a bad command line of an entry point, before Hydra starts (so no run folder
is made): a misspelt key, a wrong type, an unknown config-group option such as `goal=` or
`scenario=`, and every problem the app's own `validate` finds (a value out of range, NaN) — for
a plain run and for each job of a `-m` / `--multirun` sweep."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

CONF = Path(__file__).resolve().parent.parent / "conf"   # the repository's conf/
#: flags of Hydra's that run jobs (the rest, --cfg, --help, --info, ..., are Hydra's own)
RUN_FLAGS = ("-m", "--multirun")
#: jobs of a sweep checked before it starts (each compose takes ~30 ms)
MAX_CHECKED = 256


def _fail(prog: str, msg: str) -> None:
    print(f"{prog}: error: {msg}", file=sys.stderr)
    sys.exit(2)


def check_choice(argv: list[str], group: str, prog: str) -> None:
    """An unknown option of config group `group` stops with one line listing the options."""
    known = sorted(p.stem for p in (CONF / group).glob("*.yaml"))
    for a in argv:
        if a.startswith(f"{group}=") and "(" not in a:   # glob(...), choice(...): Hydra's
            for name in a.split("=", 1)[1].split(","):   # multirun lists too
                if name not in known:
                    _fail(prog, f"unknown {group} {name!r}; {group}s: {', '.join(known)}")


def _config_error(e: BaseException) -> str:
    from runio.checks import omegaconf_message

    msg = omegaconf_message(e)
    if "'hydra/launcher/ray'" in msg:
        msg += " (the Ray launcher is an extra: pip install -e '.[ray]')"
    elif "Could not find 'hydra/launcher/" in msg or "Could not find 'hydra/sweeper/" in msg:
        msg += " (the sweep launchers and sweepers are extras: pip install -e '.[sweep]')"
    return msg


def jobs(overrides: list[str], multirun: bool, prog: str) -> list[list[str]]:
    """The override lists of the jobs the command line runs (a sweep's, expanded by Hydra's
    own parser and basic sweeper)."""
    if not multirun:
        return [overrides]
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
    from hydra.core.override_parser.overrides_parser import OverridesParser

    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
        return [job for batch in BasicSweeper.split_arguments(parsed, None) for job in batch]
    except Exception as e:  # Hydra's override grammar errors
        _fail(prog, _config_error(e))
    return []


def check_overrides(argv: list[str], config_name: str, prog: str,
                    groups: tuple[str, ...] = (),
                    validate: Callable[[object], list[str]] | None = None) -> None:
    """Compose the config with the command line's overrides before Hydra runs, so that a wrong
    key, a wrong value or an unknown group option stops with one line (Hydra's own message
    spans several), and pass the app's config object to `validate` (a list of problems). An
    unknown option of one of `groups` gets the list of its options (`check_choice`). Under
    `-m` every job of the sweep is checked before any starts. Other flags (`--cfg`, `--help`,
    ...) and `hydra.` overrides are left to Hydra."""
    for group in groups:
        check_choice(argv, group, prog)
    flags = [a for a in argv if a.startswith("-")]
    if any(a not in RUN_FLAGS for a in flags):
        return
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    overrides = [a for a in argv if not a.startswith("-")
                 and not a.lstrip("+~").startswith(("hydra.", "hydra/"))]
    todo = jobs(overrides, bool(flags), prog)
    # Hydra's own groups (hydra/launcher=..., hydra/sweeper=...): an unknown option is one line
    own = [a for a in argv if a.lstrip("+~").startswith("hydra/")]
    with initialize_config_dir(config_dir=str(CONF), version_base=None):
        if own:
            try:
                compose(config_name, overrides=own, return_hydra_config=True)
            except Exception as e:  # an unknown option, or a plugin that is not installed
                _fail(prog, _config_error(e))
        for job in todo[:MAX_CHECKED]:
            where = f"job [{' '.join(job)}]: " if len(todo) > 1 else ""
            try:
                cfg = compose(config_name, overrides=job)
                app = OmegaConf.to_object(cfg) if validate else None
            except Exception as e:  # Hydra and OmegaConf raise several kinds: config errors
                _fail(prog, where + _config_error(e))
            problems = validate(app) if validate else []
            if problems:
                _fail(prog, where + "; ".join(problems))
