"""Perturbation layer: series in a small parameter, order by order (see :mod:`.series`)."""

from pdtk.perturbation.series import Series, expand, expand_integral, newton_polygon, observed_order, solve_implicit

__all__ = ["Series", "expand", "expand_integral", "newton_polygon", "observed_order", "solve_implicit"]
