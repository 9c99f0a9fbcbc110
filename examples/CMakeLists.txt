# Numbered C++/Python example pairs (filled in by the examples commit).
