# The paper's babbling protocol. Its values and their sources are declared once, in
# BabbleConfig (tba/config.py); a variant protocol is a file beside this one that
# overrides some of them (`tba babble=myprotocol`).
