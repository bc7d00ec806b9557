"""Reports of the paper's figures built from MLflow (tba stage=report)."""
