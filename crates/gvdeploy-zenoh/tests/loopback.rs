//! The bus on loopback: four agents' sessions (one listening on a port the system chose, the
//! others connecting to it) exchange 30 lockstep steps of broadcasts; every one arrives equal
//! to the bit; a foreign fleet's and a broken message are ignored and counted; the sessions'
//! configuration has multicast scouting off and loopback-only endpoints. CI runs it inside a
//! private network namespace that has only the loopback interface (`.ci/run`).

use gvdeploy::geometry::Vec2;
use gvdeploy::protocol::Message;
use gvdeploy_zenoh::{
    free_loopback_port, session_config, BroadcastBus, LinkFaults, LinkSecurity, Mode,
};
use std::time::Duration;

fn broadcast(fleet: u64, id: u32, step: u64) -> Message {
    Message {
        fleet,
        id,
        step,
        sent_ns: 0,
        nominal: Vec2::new(id as f64 + step as f64 * 0.1, 1.0 / (1.0 + step as f64)),
        half_extent: Vec2::new(0.2, 0.2),
        speed: Vec2::new(3.0, 3.0),
        tube: Vec2::new(0.6272, 0.6272),
        h_bound: 0.2829,
        input: Vec2::new(0.1, -0.1),
        input_change: 0.5,
        heard_floor: 0,
        heard_mask: 0,
        leash: Some(gvdeploy::voronoi::Leash {
            lo: Vec2::new(id as f64 - 0.3, 0.7),
            hi: Vec2::new(id as f64 + 0.3, 1.3),
            below: Vec2::repeat(0.1),
            above: Vec2::repeat(0.1),
            epoch: 0,
        }),
        leash_mask: 0,
    }
}

#[test]
fn four_agents_exchange_lockstep_broadcasts_to_the_last_bit() {
    let fleet = 0x5eed_0001;
    let port = free_loopback_port().unwrap();
    let hub = format!("tcp/127.0.0.1:{port}");
    let config = |i: u32| {
        let (listen, connect) = if i == 0 {
            (vec![hub.clone()], vec![])
        } else {
            (
                vec![format!("tcp/127.0.0.1:{}", free_loopback_port().unwrap())],
                vec![hub.clone()],
            )
        };
        let c =
            session_config(Mode::Peer, &listen, &connect, &LinkSecurity::Insecure, None).unwrap();
        // hygiene, read back from the configuration itself
        assert_eq!(c.get_json("scouting/multicast/enabled").unwrap(), "false");
        let endpoints = c.get_json("listen/endpoints").unwrap();
        assert!(
            endpoints.contains("127.0.0.1") && !endpoints.contains("[::]"),
            "{endpoints}"
        );
        c
    };
    let buses: Vec<BroadcastBus> = (0..4)
        .map(|i| {
            BroadcastBus::open(config(i), fleet, i, 4, (LinkFaults::default(), true), None).unwrap()
        })
        .collect();
    // let the peers meet: publish step 0 until everyone has heard everyone
    let mut met = false;
    for _ in 0..100 {
        for (i, b) in buses.iter().enumerate() {
            b.publish(&broadcast(fleet, i as u32, 0)).unwrap();
        }
        met = buses.iter().all(|b| {
            (b.wait_for_step(0, Duration::from_millis(50)).latest.iter()).all(|m| m.is_some())
        });
        if met {
            break;
        }
    }
    assert!(met, "the sessions did not meet");
    for k in 1..30u64 {
        for (i, b) in buses.iter().enumerate() {
            b.publish(&broadcast(fleet, i as u32, k)).unwrap();
        }
        for b in &buses {
            let heard = b.wait_for_step(k, Duration::from_secs(5));
            assert!(heard.complete && heard.dead.iter().all(|d| !d));
            for (j, m) in heard.latest.iter().enumerate() {
                assert_eq!(
                    *m,
                    Some(broadcast(fleet, j as u32, k)),
                    "step {k}, sender {j}"
                );
            }
        }
    }
    // on this fleet's key: a message of another fleet, and bytes that are no broadcast
    use zenoh::Wait;
    let key = format!("gvdeploy/{fleet:016x}/broadcast/3");
    let mut foreign = broadcast(fleet, 3, 99);
    foreign.fleet = 0xbad;
    let before = buses[0].counts().0;
    for _ in 0..50 {
        let s = buses[3].session();
        s.put(&key, gvdeploy_zenoh::wire::encode(&foreign).to_vec())
            .wait()
            .unwrap();
        s.put(&key, b"not a broadcast".to_vec()).wait().unwrap();
        std::thread::sleep(Duration::from_millis(20));
        if buses[0].counts().0 >= before + 2 {
            break;
        }
    }
    assert!(buses[0].counts().0 >= before + 2, "{:?}", buses[0].counts());
    // and never used: sender 3 is still at its step 29
    let heard = buses[0].wait_for_step(29, Duration::from_millis(10));
    assert_eq!(heard.latest[3], Some(broadcast(fleet, 3, 29)));
    // membership: a session that closes loses its liveliness token, and the others see it
    let mut buses = buses;
    drop(buses.pop());
    let mut seen = false;
    for _ in 0..100 {
        seen = buses[0].wait_for_step(30, Duration::from_millis(50)).dead[3];
        if seen {
            break;
        }
    }
    assert!(seen, "agent 4's token did not disappear");
}

#[test]
fn injected_loss_and_jitter_drop_and_delay_what_a_bus_hears() {
    let fleet = 0x5eed_0002;
    let hub = format!("tcp/127.0.0.1:{}", free_loopback_port().unwrap());
    let faults = LinkFaults {
        loss: 0.3,
        delay: Duration::from_millis(30),
        jitter: Duration::from_millis(20),
        seed: 9,
        ..LinkFaults::default()
    };
    let a = BroadcastBus::open(
        session_config(
            Mode::Peer,
            std::slice::from_ref(&hub),
            &[],
            &LinkSecurity::Insecure,
            None,
        )
        .unwrap(),
        fleet,
        0,
        2,
        // dropped on arrival, as in real time
        (faults, false),
        None,
    )
    .unwrap();
    let b = BroadcastBus::open(
        session_config(
            Mode::Peer,
            &[],
            std::slice::from_ref(&hub),
            &LinkSecurity::Insecure,
            None,
        )
        .unwrap(),
        fleet,
        1,
        2,
        (LinkFaults::default(), false),
        None,
    )
    .unwrap();
    // meet first, on the first step the draws do not lose
    let first = (0..).find(|&s| faults.draw(1, 0, s).is_some()).unwrap();
    let mut met = false;
    for _ in 0..100 {
        b.publish(&broadcast(fleet, 1, first)).unwrap();
        if a.wait_for_step(first, Duration::from_millis(60)).latest[1].is_some() {
            met = true;
            break;
        }
    }
    assert!(met, "the sessions did not meet");
    let (mut heard, mut lost) = (0, 0);
    for k in first + 1..first + 60 {
        let sent = std::time::Instant::now();
        b.publish(&broadcast(fleet, 1, k)).unwrap();
        let v = a.wait_for_step(k, Duration::from_millis(200));
        let got = v.latest[1].is_some_and(|m| m.step == k);
        assert_eq!(got, faults.draw(1, 0, k).is_some(), "step {k}");
        if got {
            heard += 1;
            assert!(
                sent.elapsed() >= Duration::from_millis(30),
                "delay not applied"
            );
        } else {
            lost += 1;
        }
    }
    println!("{heard} heard, {lost} lost, counts {:?}", a.counts());
    assert!(lost >= 8 && heard >= 30 && a.counts().1 >= lost);
}
