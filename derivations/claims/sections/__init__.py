"""One module per part of the paper; importing a module registers its claims."""
