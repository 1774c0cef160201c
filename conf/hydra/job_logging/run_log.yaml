# The entry points' lines: as they are on stdout, and with their time in <run dir>/<job>.log
# (train.log, plan.log, joint.log). Errors go to stderr only.
version: 1
formatters:
  plain:
    format: "%(message)s"
  stamped:
    format: "%(asctime)s %(message)s"
handlers:
  console:
    class: logging.StreamHandler
    formatter: plain
    stream: ext://sys.stdout
  file:
    class: logging.FileHandler
    formatter: stamped
    filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
root:
  level: WARNING
  handlers: [console, file]
loggers:
  run:
    level: INFO
disable_existing_loggers: false
