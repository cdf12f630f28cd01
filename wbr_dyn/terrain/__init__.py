"""Terrains as exact height functions (:mod:`.kinds`) and terrain files (:mod:`.files`)."""
