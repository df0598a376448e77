from customlit.cli import main

raise SystemExit(main())
