"""The applications on top of the library: the runs behind the commands (`apps.train`,
`apps.plan`, `apps.joint`, `apps.partner`, each a dataclass schema, `validate` and `run`), the
bench report (`apps.partner_report`) and the Hydra entry points themselves (`apps.cli`)."""
