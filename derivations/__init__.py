"""Model derivations: one module per model, plus the shared mechanics and hybrid-system layers."""
