"""make report: both papers reproduced, its runs, computations, figures and Markdown; the
similarity calculator of paper 000."""
