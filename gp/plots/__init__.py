"""A run's pictures: fitness.png and front.png, drawn from data handed in."""
