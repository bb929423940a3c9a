"""The CLI's subcommands, one module each; :mod:`passo.cli` registers every module found here."""
