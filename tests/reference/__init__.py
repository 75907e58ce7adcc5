"""Reference checks of the model against independent computations, and the independent
computations the other tests use: ``ivp`` (a solve_ivp integration of the impact-free
model) and ``systems`` (systems with known Lyapunov exponents)."""
