from vdyn.cli import main

main()
