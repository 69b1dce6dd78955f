// Replaced by the first plan/ sources.
