(* Paper.v -- a Coq library of the objects of F. Thomas, "Approaching Dual
   Quaternions From Matrix Algebra" (IEEE Trans. Robotics, 2014).

   Purpose: a foundation on which certificates can re-derive the paper's
   claims in Coq (from the definitions below) rather than restate the result
   that sympy computed.  Every object is named as in the paper and carries a
   comment naming its equation.  Only the Coq standard library is used
   (Reals + ring/field); every proof is by computation (cbn) and the
   decision procedures `ring`/`field`, with no search tactics, no axioms of
   our own and nothing left unproved.

   Layout: the paper's objects and claims of Section II, by hand, over the
   operations of Matrices.v (real 4x4 and 3x3 matrices, determinants, dual
   numbers and dual matrices); a changed entry of (2), (3), A_i or B_i is
   rejected within seconds.

   The matrix operations and dual numbers are Matrices.v (compile it first: coqc -q Matrices.v). *)

From Coq Require Import Reals Ring Field.
Require Import Matrices.
Open Scope R_scope.
Open Scope M4_scope.

(* ------------------------------------------------------------------------ *)
(* 2. The paper's isoclinic matrices and bases (Section II)                  *)
(* ------------------------------------------------------------------------ *)

(* NOTE for users: the standard library's Reals also defines a constant
   `A1` (Coq.Reals.Cos_rel.A1 : R -> nat -> R).  Inside this file the
   paper's A1 below shadows it; a file that does `Require Import Reals`
   AFTER importing this library gets Reals' A1 back -- import Reals first,
   or write `Paper.A1`. *)

(* (2): the left-isoclinic rotation matrix R^L, entrywise as printed. *)
Definition RL (l0 l1 l2 l3 : R) : M4 := mkM4
  l0    (- l3) l2     (- l1)
  l3    l0     (- l1) (- l2)
  (- l2) l1    l0     (- l3)
  l1    l2     l3     l0.

(* (3): the right-isoclinic rotation matrix R^R, entrywise as printed. *)
Definition RR (r0 r1 r2 r3 : R) : M4 := mkM4
  r0     (- r3) r2     r1
  r3     r0     (- r1) r2
  (- r2) r1     r0     r3
  (- r1) (- r2) (- r3) r0.

(* The bases below (7), (8): A_i and B_i, as printed; they are also the
   coefficient matrices of l_i in (2) and of r_i in (3) (lemmas eq7, eq8). *)
Definition A1 : M4 := mkM4
  0 0 0 (-1)
  0 0 (-1) 0
  0 1 0 0
  1 0 0 0.
Definition A2 : M4 := mkM4
  0 0 1 0
  0 0 0 (-1)
  (-1) 0 0 0
  0 1 0 0.
Definition A3 : M4 := mkM4
  0 (-1) 0 0
  1 0 0 0
  0 0 0 (-1)
  0 0 1 0.
Definition B1 : M4 := mkM4
  0 0 0 1
  0 0 (-1) 0
  0 1 0 0
  (-1) 0 0 0.
Definition B2 : M4 := mkM4
  0 0 1 0
  0 0 0 1
  (-1) 0 0 0
  0 (-1) 0 0.
Definition B3 : M4 := mkM4
  0 (-1) 0 0
  1 0 0 0
  0 0 0 1
  0 0 (-1) 0.

(* (7): R^L = l0 I + l1 A1 + l2 A2 + l3 A3. *)
Lemma eq7 : forall l0 l1 l2 l3 : R,
  RL l0 l1 l2 l3 = l0 *s I4 +m l1 *s A1 +m l2 *s A2 +m l3 *s A3.
Proof. mat_ring. Qed.

(* (8): R^R = r0 I + r1 B1 + r2 B2 + r3 B3. *)
Lemma eq8 : forall r0 r1 r2 r3 : R,
  RR r0 r1 r2 r3 = r0 *s I4 +m r1 *s B1 +m r2 *s B2 +m r3 *s B3.
Proof. mat_ring. Qed.

(* (9): A1^2 = A2^2 = A3^2 = A1 A2 A3 = -I  (holds as printed).  The squares
   here; A1 A2 A3 = -I (eq9_A1A2A3) and the conjunction `eq9` after (11). *)
Lemma eq9_A1_sq : A1 *m A1 = mneg I4.
Proof. mat_ring. Qed.
Lemma eq9_A2_sq : A2 *m A2 = mneg I4.
Proof. mat_ring. Qed.
Lemma eq9_A3_sq : A3 *m A3 = mneg I4.
Proof. mat_ring. Qed.

(* (10): B1^2 = B2^2 = B3^2 = B1 B2 B3 = -I  (holds as printed).  The squares
   here; B1 B2 B3 = -I (eq10_B1B2B3) and the conjunction `eq10` below. *)
Lemma eq10_B1_sq : B1 *m B1 = mneg I4.
Proof. mat_ring. Qed.
Lemma eq10_B2_sq : B2 *m B2 = mneg I4.
Proof. mat_ring. Qed.
Lemma eq10_B3_sq : B3 *m B3 = mneg I4.
Proof. mat_ring. Qed.

(* (11): A1 A2 = A3, A2 A3 = A1, A3 A1 = A2,
         A2 A1 = -A3, A3 A2 = -A1, A1 A3 = -A2  (holds as printed). *)
Lemma eq11_A1A2 : A1 *m A2 = A3.
Proof. mat_ring. Qed.
Lemma eq11_A2A3 : A2 *m A3 = A1.
Proof. mat_ring. Qed.
Lemma eq11_A3A1 : A3 *m A1 = A2.
Proof. mat_ring. Qed.
Lemma eq11_A2A1 : A2 *m A1 = mneg A3.
Proof. mat_ring. Qed.
Lemma eq11_A3A2 : A3 *m A2 = mneg A1.
Proof. mat_ring. Qed.
Lemma eq11_A1A3 : A1 *m A3 = mneg A2.
Proof. mat_ring. Qed.
Lemma eq11 : A1 *m A2 = A3 /\ A2 *m A3 = A1 /\ A3 *m A1 = A2
          /\ A2 *m A1 = mneg A3 /\ A3 *m A2 = mneg A1 /\ A1 *m A3 = mneg A2.
Proof.
  exact (conj eq11_A1A2 (conj eq11_A2A3 (conj eq11_A3A1
        (conj eq11_A2A1 (conj eq11_A3A2 eq11_A1A3))))).
Qed.

(* The last equality of (9), from (11) and the first ones. *)
Lemma eq9_A1A2A3 : A1 *m A2 *m A3 = mneg I4.
Proof. rewrite eq11_A1A2; exact eq9_A3_sq. Qed.
Lemma eq9 : A1 *m A1 = mneg I4 /\ A2 *m A2 = mneg I4 /\ A3 *m A3 = mneg I4
         /\ A1 *m A2 *m A3 = mneg I4.
Proof. exact (conj eq9_A1_sq (conj eq9_A2_sq (conj eq9_A3_sq eq9_A1A2A3))). Qed.

(* "Likewise" for the B_i (the paper's text after (11); summarised in (13)). *)
Lemma eq11_B1B2 : B1 *m B2 = B3.
Proof. mat_ring. Qed.
Lemma eq11_B2B3 : B2 *m B3 = B1.
Proof. mat_ring. Qed.
Lemma eq11_B3B1 : B3 *m B1 = B2.
Proof. mat_ring. Qed.
Lemma eq11_B2B1 : B2 *m B1 = mneg B3.
Proof. mat_ring. Qed.
Lemma eq11_B3B2 : B3 *m B2 = mneg B1.
Proof. mat_ring. Qed.
Lemma eq11_B1B3 : B1 *m B3 = mneg B2.
Proof. mat_ring. Qed.
Lemma eq11_B : B1 *m B2 = B3 /\ B2 *m B3 = B1 /\ B3 *m B1 = B2
            /\ B2 *m B1 = mneg B3 /\ B3 *m B2 = mneg B1 /\ B1 *m B3 = mneg B2.
Proof.
  exact (conj eq11_B1B2 (conj eq11_B2B3 (conj eq11_B3B1
        (conj eq11_B2B1 (conj eq11_B3B2 eq11_B1B3))))).
Qed.

(* The last equality of (10), from the B-analogue of (11). *)
Lemma eq10_B1B2B3 : B1 *m B2 *m B3 = mneg I4.
Proof. rewrite eq11_B1B2; exact eq10_B3_sq. Qed.
Lemma eq10 : B1 *m B1 = mneg I4 /\ B2 *m B2 = mneg I4 /\ B3 *m B3 = mneg I4
          /\ B1 *m B2 *m B3 = mneg I4.
Proof. exact (conj eq10_B1_sq (conj eq10_B2_sq (conj eq10_B3_sq eq10_B1B2B3))). Qed.

(* (12): the product table of {I, A1, A2, A3} (row times column). *)
Lemma eq12 :
     I4 *m I4 = I4 /\ I4 *m A1 = A1 /\ I4 *m A2 = A2 /\ I4 *m A3 = A3
  /\ A1 *m I4 = A1 /\ A1 *m A1 = mneg I4 /\ A1 *m A2 = A3 /\ A1 *m A3 = mneg A2
  /\ A2 *m I4 = A2 /\ A2 *m A1 = mneg A3 /\ A2 *m A2 = mneg I4 /\ A2 *m A3 = A1
  /\ A3 *m I4 = A3 /\ A3 *m A1 = A2 /\ A3 *m A2 = mneg A1 /\ A3 *m A3 = mneg I4.
Proof.
  repeat split; first [ apply mmul_I4_l | apply mmul_I4_r
    | apply eq9_A1_sq | apply eq9_A2_sq | apply eq9_A3_sq
    | apply eq11_A1A2 | apply eq11_A2A3 | apply eq11_A3A1
    | apply eq11_A2A1 | apply eq11_A3A2 | apply eq11_A1A3 ].
Qed.

(* (13): the product table of {I, B1, B2, B3} (row times column). *)
Lemma eq13 :
     I4 *m I4 = I4 /\ I4 *m B1 = B1 /\ I4 *m B2 = B2 /\ I4 *m B3 = B3
  /\ B1 *m I4 = B1 /\ B1 *m B1 = mneg I4 /\ B1 *m B2 = B3 /\ B1 *m B3 = mneg B2
  /\ B2 *m I4 = B2 /\ B2 *m B1 = mneg B3 /\ B2 *m B2 = mneg I4 /\ B2 *m B3 = B1
  /\ B3 *m I4 = B3 /\ B3 *m B1 = B2 /\ B3 *m B2 = mneg B1 /\ B3 *m B3 = mneg I4.
Proof.
  repeat split; first [ apply mmul_I4_l | apply mmul_I4_r
    | apply eq10_B1_sq | apply eq10_B2_sq | apply eq10_B3_sq
    | apply eq11_B1B2 | apply eq11_B2B3 | apply eq11_B3B1
    | apply eq11_B2B1 | apply eq11_B3B2 | apply eq11_B1B3 ].
Qed.

(* Property 2 of Section II (and the second equality of (6)): a left- and a
   right-isoclinic matrix commute, R^L R^R = R^R R^L. *)
Lemma prop2_RL_RR_comm : forall l0 l1 l2 l3 r0 r1 r2 r3 : R,
  RL l0 l1 l2 l3 *m RR r0 r1 r2 r3 = RR r0 r1 r2 r3 *m RL l0 l1 l2 l3.
Proof. mat_ring. Qed.

(* (14): A_i B_j = B_j A_i for i, j = 1, 2, 3 -- as the paper says, "a
   consequence of the commutativity of left- and right-isoclinic rotations":
   A_i and B_j are (2) and (3) at unit coefficient vectors. *)
Lemma A1_RL : A1 = RL 0 1 0 0.
Proof. mat_ring. Qed.
Lemma A2_RL : A2 = RL 0 0 1 0.
Proof. mat_ring. Qed.
Lemma A3_RL : A3 = RL 0 0 0 1.
Proof. mat_ring. Qed.
Lemma B1_RR : B1 = RR 0 1 0 0.
Proof. mat_ring. Qed.
Lemma B2_RR : B2 = RR 0 0 1 0.
Proof. mat_ring. Qed.
Lemma B3_RR : B3 = RR 0 0 0 1.
Proof. mat_ring. Qed.

Lemma eq14 :
     A1 *m B1 = B1 *m A1 /\ A1 *m B2 = B2 *m A1 /\ A1 *m B3 = B3 *m A1
  /\ A2 *m B1 = B1 *m A2 /\ A2 *m B2 = B2 *m A2 /\ A2 *m B3 = B3 *m A2
  /\ A3 *m B1 = B1 *m A3 /\ A3 *m B2 = B2 *m A3 /\ A3 *m B3 = B3 *m A3.
Proof.
  rewrite A1_RL, A2_RL, A3_RL, B1_RR, B2_RR, B3_RR.
  repeat split; apply prop2_RL_RR_comm.
Qed.

(* Property 1 of Section II: the product of two left- (right-) isoclinic
   matrices is left- (right-) isoclinic; its coefficients are the quaternion
   product given by the tables (12) and (13). *)
Definition qmul0 (a0 a1 a2 a3 b0 b1 b2 b3 : R) : R := a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3.
Definition qmul1 (a0 a1 a2 a3 b0 b1 b2 b3 : R) : R := a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2.
Definition qmul2 (a0 a1 a2 a3 b0 b1 b2 b3 : R) : R := a0 * b2 + a2 * b0 + a3 * b1 - a1 * b3.
Definition qmul3 (a0 a1 a2 a3 b0 b1 b2 b3 : R) : R := a0 * b3 + a3 * b0 + a1 * b2 - a2 * b1.

Lemma prop1_RL_mul : forall a0 a1 a2 a3 b0 b1 b2 b3 : R,
  RL a0 a1 a2 a3 *m RL b0 b1 b2 b3 =
  RL (qmul0 a0 a1 a2 a3 b0 b1 b2 b3) (qmul1 a0 a1 a2 a3 b0 b1 b2 b3)
     (qmul2 a0 a1 a2 a3 b0 b1 b2 b3) (qmul3 a0 a1 a2 a3 b0 b1 b2 b3).
Proof. intros; unfold qmul0, qmul1, qmul2, qmul3; mat_ring. Qed.

Lemma prop1_RR_mul : forall a0 a1 a2 a3 b0 b1 b2 b3 : R,
  RR a0 a1 a2 a3 *m RR b0 b1 b2 b3 =
  RR (qmul0 a0 a1 a2 a3 b0 b1 b2 b3) (qmul1 a0 a1 a2 a3 b0 b1 b2 b3)
     (qmul2 a0 a1 a2 a3 b0 b1 b2 b3) (qmul3 a0 a1 a2 a3 b0 b1 b2 b3).
Proof. intros; unfold qmul0, qmul1, qmul2, qmul3; mat_ring. Qed.

(* (4), (5): (2) and (3) are orthogonal exactly when their coefficients have
   unit norm: (R^L)^T R^L = (l0^2 + l1^2 + l2^2 + l3^2) I, and likewise. *)
Lemma eq4_RL_orth : forall l0 l1 l2 l3 : R,
  mtr (RL l0 l1 l2 l3) *m RL l0 l1 l2 l3 = (l0 ^ 2 + l1 ^ 2 + l2 ^ 2 + l3 ^ 2) *s I4.
Proof. mat_ring. Qed.
Lemma eq5_RR_orth : forall r0 r1 r2 r3 : R,
  mtr (RR r0 r1 r2 r3) *m RR r0 r1 r2 r3 = (r0 ^ 2 + r1 ^ 2 + r2 ^ 2 + r3 ^ 2) *s I4.
Proof. mat_ring. Qed.
Lemma eq4_RL_rotation : forall l0 l1 l2 l3 : R,
  l0 ^ 2 + l1 ^ 2 + l2 ^ 2 + l3 ^ 2 = 1 ->
  mtr (RL l0 l1 l2 l3) *m RL l0 l1 l2 l3 = I4 /\ det4 (RL l0 l1 l2 l3) = 1.
Proof.
  intros l0 l1 l2 l3 H; split.
  - rewrite eq4_RL_orth, H; mat_ring.
  - replace (det4 (RL l0 l1 l2 l3)) with ((l0 ^ 2 + l1 ^ 2 + l2 ^ 2 + l3 ^ 2) ^ 2)
      by (unfold det4, det3; cbn; ring).
    rewrite H; ring.
Qed.
Lemma eq5_RR_rotation : forall r0 r1 r2 r3 : R,
  r0 ^ 2 + r1 ^ 2 + r2 ^ 2 + r3 ^ 2 = 1 ->
  mtr (RR r0 r1 r2 r3) *m RR r0 r1 r2 r3 = I4 /\ det4 (RR r0 r1 r2 r3) = 1.
Proof.
  intros r0 r1 r2 r3 H; split.
  - rewrite eq5_RR_orth, H; mat_ring.
  - replace (det4 (RR r0 r1 r2 r3)) with ((r0 ^ 2 + r1 ^ 2 + r2 ^ 2 + r3 ^ 2) ^ 2)
      by (unfold det4, det3; cbn; ring).
    rewrite H; ring.
Qed.

(* Errata: none in the statements formalised here.  (2), (3), the A_i, B_i
   printed below (7), (8), and (7)-(14) all hold as printed for these
   matrices, so no "printed:" variant is needed in this file.

   `Print Assumptions eq9.` (Coq 8.16.1; the same list for
   prop2_RL_RR_comm, m4d_get_mul and eq4_RL_rotation) reports only the
   axioms of the standard library's real numbers, nothing of this file:
     Axioms:
     ClassicalDedekindReals.sig_forall_dec
       : forall P : nat -> Prop,
         (forall n : nat, {P n} + {~ P n}) ->
         {n : nat | ~ P n} + {forall n : nat, P n}
     FunctionalExtensionality.functional_extensionality_dep
       : forall (A : Type) (B : A -> Type) (f g : forall x : A, B x),
         (forall x : A, f x = g x) -> f = g
*)
