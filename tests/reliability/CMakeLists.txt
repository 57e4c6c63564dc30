# reliability tests (bad-input corpus, atomic save under kill)
