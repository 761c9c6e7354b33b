"""One module per command, each with run(args) -> exit status; pyrender_app/cli.py parses and dispatches."""
