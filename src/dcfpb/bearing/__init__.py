"""The bearing model: friction laws, frictional heating, the Numba kernels and their pure-Python
twins, the rigid-mass simulation, calibration to T05, orbits, ground-motion intensity and input bounds."""
