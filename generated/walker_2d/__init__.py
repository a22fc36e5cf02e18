"""Generated simulators of model `walker_2d` (2D straight-legged point-foot walker (general mass distribution); Coleman 1998, ch. 5).

Files: walker_2d.h / walker_2d.c (C99) and walker_2d_np.py (numpy). Do not edit: run
`pdtk regenerate`.
"""
