"""Generated simulators of model `oblique_disk` (rolling disk with two oblique masses on a frictionless fork; Coleman 1998, Sec. 3.3).

Files: oblique_disk.h / oblique_disk.c (C99) and oblique_disk_np.py (numpy). Do not edit: run
`pdtk regenerate`.
"""
