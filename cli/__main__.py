from flexure.cli._app import run

run()
