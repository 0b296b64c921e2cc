# populated by the eval module
