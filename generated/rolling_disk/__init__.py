"""Generated simulators of model `rolling_disk` (disk rolling without slip on a level plane (general axisymmetric inertia); Coleman 1998, Sec. 3.2, App. D).

Files: rolling_disk.h / rolling_disk.c (C99) and rolling_disk_np.py (numpy). Do not edit: run
`pdtk regenerate`.
"""
