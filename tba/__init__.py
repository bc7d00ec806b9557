"""tba: tool-body assimilation (Takahashi, Ogata et al. 2015), reproduced and extended."""

import os

# MuJoCo picks its GL backend, and Mesa its thread count, when first loaded: they must be
# set before anything imports mujoco or dm_control. EGL renders offscreen on the CPU; Mesa's
# worker threads slow both rendering and physics on a small machine.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
os.environ.setdefault("LP_NUM_THREADS", "0")

__version__ = "0.1.0"
