"""What a method computes: the method registry, the user's options, the paper's equations and the float64 reference."""
