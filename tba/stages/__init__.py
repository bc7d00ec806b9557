"""Pipeline stages, one module each (tba.stages.NAME.run(cfg)), in pipeline order."""

STAGES = ("babble", "features", "body", "tools", "generate", "evaluate", "report")
