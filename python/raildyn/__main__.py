from raildyn.cli import main

main()
