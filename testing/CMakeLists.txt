# populated by the testing module
