# populated by the io module
