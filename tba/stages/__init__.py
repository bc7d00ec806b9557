"""Pipeline stages, one module each (tba.stages.NAME.run(cfg)), in pipeline order (tba.config.STAGES)."""
