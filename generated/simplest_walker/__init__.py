"""Generated simulators of model `simplest_walker` (the simplest walking model (point masses, eta -> 0); Coleman 1998, Sec. 5.5; Garcia et al. 1998).

Files: simplest_walker.h / simplest_walker.c (C99) and simplest_walker_np.py (numpy). Do not edit: run
`pdtk regenerate`.
"""
