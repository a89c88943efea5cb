#!/usr/bin/env bash
# The web view: set up, then run the simulated P-Rob 3 with the view until Ctrl-C; open the URL
# it prints (http://127.0.0.1:8080/?token=...). Extra arguments go to star-deploy, e.g.
# --set WebView.Port=0 (any free port) or --set WebView.TokenFile=$HOME/.star-token.
exec bash "$(dirname "${BASH_SOURCE[0]}")/run-deployment.sh" cfg/deployments/prob3_sim_view.xml "$@"
