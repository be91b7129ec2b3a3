"""The reference agent a1: the red-cube picker's transition blocks."""
