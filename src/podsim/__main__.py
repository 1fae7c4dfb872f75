from podsim.cli import main

main()
