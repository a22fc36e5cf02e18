"""Generated simulators of model `rimless_wheel_2d` (2D rimless spoked wheel on a slope; Coleman 1998, ch. 2 and App. C).

Files: rimless_wheel_2d.h / rimless_wheel_2d.c (C99) and rimless_wheel_2d_np.py (numpy). Do not edit: run
`pdtk regenerate`.
"""
