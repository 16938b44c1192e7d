# No obstacles at all: the PSO alone; a baseline for iteration counts.
obstacles: []
