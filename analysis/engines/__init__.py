"""The engines against each other: the engine check and the reproductions side by side."""
