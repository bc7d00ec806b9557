"""Goal-image evaluation: the methods compared, their statistics, figures and recording."""
