"""The build's own checks: dependency closure, flight budgets, stack usage, and the test runner."""
